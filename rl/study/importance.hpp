#pragma once
// Which parameters mattered in a study: a first-order variance decomposition of
// the finished trials' values. Each parameter's values are cut into bins (its
// choices, or for numbers up to kImportanceBins groups of equal count by rank,
// so log scaling does not matter), and its effect is the share of the values'
// spread that the bin means explain: Hays' omega^2 = (SS_between - (k - 1)
// MS_within) / (SS_total + MS_within), the correlation ratio eta^2 less what k
// bins explain by chance alone (eta^2 of a parameter that did nothing is about
// (k - 1) / (n - 1); its omega^2 about 0). These are fANOVA's main effects
// without its random forest (Hutter et al. 2014, Optuna's default evaluator):
// interactions are credited to no one. Importances are the omega^2 normalised
// to sum to 1, as Optuna reports them (all 0 when none explains anything).

#include <string>
#include <vector>

#include "rl/study/search_space.hpp"
#include "rl/study/trial.hpp"

namespace rl::study {

inline constexpr int kImportanceBins = 5;

struct ParamImportance {
  std::string name;
  double importance = 0;     ///< share of the explained spread, summing to 1 over params
  double omega_squared = 0;  ///< the share of the spread of values it explains alone, in [0, 1]
};

/// The importance of each parameter of `space` over the COMPLETE trials of
/// `history` with a finite value and a value for every parameter, most
/// important first. Needs at least two such trials with different values;
/// otherwise every importance is 0.
std::vector<ParamImportance> param_importances(const SearchSpace& space,
                                               const std::vector<Trial>& history);

}  // namespace rl::study
