# ground/: the training toolchain (recurrent PPO, checkpoints, weight export).
add_subdirectory(nn)
add_subdirectory(ppo)
add_subdirectory(export)
add_subdirectory(train)
add_subdirectory(onnx)
