#pragma once
// What a finished study shows: its plots and REPORT.md, from the stored trials
// and the summary study mode wrote.
//
//   history.png        each complete trial's value and the best so far, by trial number
//   slice_<param>.png  each complete trial's value against one parameter
//   importances.png    which parameters mattered (rl/study/importance.hpp)
//   best_curves.png    the training curves of the best trials (their first seed)
//   REPORT.md          the study, the best configuration, the final word on fresh
//                      seeds, the importances and the best trials, with the plots

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "rl/study/storage.hpp"
#include "rl/study/study_file.hpp"

namespace rl::app::study {

/// Writes the plots and REPORT.md into `out`; `summary` is summary.json's content.
void write_study_report(const rl::study::StudyFile& file,
                        const std::vector<rl::study::StoredTrial>& trials,
                        const nlohmann::json& summary, const std::filesystem::path& out);

}  // namespace rl::app::study
