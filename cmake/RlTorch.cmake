# LibTorch from Debian (libtorch-dev), and a precompiled header for it: torch/torch.h
# alone costs about 15 s per translation unit, so every target that includes it
# reuses one precompiled copy.
find_package(Torch REQUIRED)

# rl_target_torch_pch(TARGET): TARGET uses the precompiled torch headers. The first
# target (rl_torch) builds them; every other one reuses that copy, which works
# because all our targets compile with the same flags.
function(rl_target_torch_pch target)
  if(target STREQUAL "rl_torch")
    target_precompile_headers(${target} PRIVATE <torch/torch.h>)
  else()
    target_precompile_headers(${target} REUSE_FROM rl_torch)
  endif()
endfunction()
