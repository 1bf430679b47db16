# ground/ppo/: recurrent PPO - Gaussian head, clipped loss with adaptive clip, returns
# and advantages, running observation normaliser, Adam with gradient-norm clipping,
# rollout storage with the 60-step window minibatch generator, the updater.
add_library(pinpoint_ppo STATIC
  returns.cpp
  normaliser.cpp
  adam.cpp
  rollout.cpp
  ppo.cpp
)
target_include_directories(pinpoint_ppo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinpoint_ppo PUBLIC pinpoint_nn)
pinpoint_warnings(pinpoint_ppo)

pinpoint_add_test(NAME test_ppo_loss SOURCES test_ppo_loss.cpp LIBS pinpoint_ppo)
pinpoint_add_test(NAME test_ppo_returns SOURCES test_ppo_returns.cpp LIBS pinpoint_ppo)
pinpoint_add_test(NAME test_ppo_normaliser SOURCES test_ppo_normaliser.cpp LIBS pinpoint_ppo)
pinpoint_add_test(NAME test_ppo_adam SOURCES test_ppo_adam.cpp LIBS pinpoint_ppo)
pinpoint_add_test(NAME test_ppo_rollout SOURCES test_ppo_rollout.cpp LIBS pinpoint_ppo)
pinpoint_add_test(NAME test_ppo_update SOURCES test_ppo_update.cpp LIBS pinpoint_ppo)
pinpoint_add_test(NAME test_ppo_shard_exchange SOURCES test_ppo_shard_exchange.cpp LIBS pinpoint_ppo)
pinpoint_add_benchmark(NAME bench_ppo SOURCES bench_ppo.cpp LIBS pinpoint_ppo)
