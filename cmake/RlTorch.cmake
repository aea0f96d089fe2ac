# LibTorch from Debian (libtorch-dev), and a precompiled header for it: torch/torch.h
# alone costs about 15 s per translation unit, so every target that includes it
# reuses one precompiled copy.
find_package(Torch REQUIRED)

# rl_target_torch_pch(TARGET): TARGET precompiles the torch headers it uses.
function(rl_target_torch_pch target)
  target_precompile_headers(${target} PRIVATE <torch/torch.h>)
endfunction()
