env_kwargs.map_name=4x4
learning_rte: 0.1
