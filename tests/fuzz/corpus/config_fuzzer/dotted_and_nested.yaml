hidden=256,256
train.total_steps: 1000
env_kwargs:
  map_name: 8x8
  is_slippery: false
# a comment
