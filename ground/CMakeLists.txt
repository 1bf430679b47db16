# ground/: the training toolchain (recurrent PPO, checkpoints, weight export).
add_subdirectory(export)
