# A hostile scenario (tests/app/hostile_scenarios_test.cc): one bad fault repeated 150 times (under the count cap of 200): the first 50 errors and a count
# MBZIRC 2020 Challenge 1, as the paper's Table 1 and its simulated arena (Section 7) give it.
# Positions are in the arena frame: x along the arena's length, y along its width, z up,
# origin on the ground at the centre. Angles in degrees.
name: challenge1
seed: 1
duration_s: 900
arena:
  size_m: [100, 60, 20]          # Section 7's simulated arena (Table 1 says 100 x 40 x 20)
  yaw_from_north_deg: 18
  takeoff_zone: {center_m: [0, 0], size_m: [10, 10]}
target:
  path: {shape: lemniscate, center_m: [0, 0, 10], length_m: 50, width_m: 20,
         yaw_deg: 0, pitch_deg: 0, roll_deg: 0}
  speed_schedule:                # Table 1: 3 m/s for the first 7 minutes, 7 m/s for the last 8
    - {until_s: 420, speed_mps: 3}
    - {until_s: 900, speed_mps: 7}
  ball: {diameter_m: 0.10, mass_kg: 0.06, tether_m: 1.45, release_force_n: 4.0}
balloons:
  count: 5
  diameter_m: 0.6                # Table 1 (the introduction says 65 cm)
  pole_height_m: 1.5
  positions_m: [[-38, 20], [-20, -22], [15, 18], [32, -15], [42, 22]]
wind: {mean_mps: [0, 0, 0], gust_mps: 0}
uavs:
  - {id: uav1, role: grabber, start_m: [-3, -3]}
  - {id: uav2, role: grabber, start_m: [3, -3]}
  - {id: uav3, role: popper, start_m: [0, 3]}
faults: [&f {at_s: 1, kind: nonsense}, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
cameras:                         # intrinsics, rates and mounts of each interceptor's cameras
  hand:   {width_px: 1280, height_px: 720, hfov_deg: 70, rate_hz: 30, tilt_deg: 0}
  gimbal: {width_px: 640, height_px: 480, hfov_deg: 100, rate_hz: 10, tilt_deg: 10}
  down:   {width_px: 320, height_px: 240, hfov_deg: 90, rate_hz: 5, tilt_deg: 90}
  stress: {noise_sigma: 0, motion_blur: false, exposure_ms: 10, glare: false, distractors: 0}  # on request
vehicle: {mass_kg: 10, max_speed_mps: 8.333, max_climb_mps: 3, max_descent_mps: 2,
          max_tilt_deg: 35, max_yaw_rate_deg: 90, velocity_rise_s: 1.0, arm_reach_m: 0.7,
          gripper_radius_m: 0.3, arm_height_m: 0.06, command_timeout_s: 0.5}
