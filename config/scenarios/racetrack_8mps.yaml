# A user's scenario: an 8 m/s racetrack from the start, for campaigns around it. Its randomize
# block keeps the path and the speed schedule, so `campaign --randomize` varies only the
# balloons, the wind and the starts (`interceptor config show FILE --seed N` prints a draw).
# Positions are in the arena frame: x along the arena's length, y along its width, z up,
# origin on the ground at the centre. Angles in degrees.
name: racetrack_8mps
seed: 1
duration_s: 900
target:
  path: {shape: racetrack, center_m: [0, 0, 10], length_m: 60, width_m: 20,
         yaw_deg: 0, pitch_deg: 0, roll_deg: 0}
  speed_schedule:
    - {until_s: 900, speed_mps: 8}
balloons: {count: 5, random: true}
uavs:
  - {id: uav1, role: grabber, start_m: [-3, -3]}
  - {id: uav2, role: grabber, start_m: [3, -3]}
  - {id: uav3, role: popper, start_m: [0, 3]}
randomize:
  target.path: keep
  target.speed_schedule: keep
