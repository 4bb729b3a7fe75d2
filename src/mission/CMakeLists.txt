interceptor_library(mission
  SOURCES agent.cc knowledge.cc master_follower.cc mission_config.cc
          tasks/task_util.cc tasks/make_task.cc tasks/takeoff.cc tasks/explore_grab.cc tasks/track.cc
          tasks/grab_standby.cc tasks/grab.cc tasks/explore_pop.cc tasks/pop.cc tasks/land.cc
  PUBLIC_DEPS interceptor::guidance interceptor::estimation interceptor::msgs)
