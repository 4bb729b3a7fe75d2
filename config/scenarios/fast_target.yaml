# A fast target from the start: the challenge's arena, balloons and team, the ball at 6-8 m/s
# for the whole mission. `campaign --randomize` draws the path (shape, size, centre, tilt), the
# speed, the balloons, the wind and the starts around it, as for the default scenario; this is
# the fast band that `--guidance pursuit` and `--guidance standoff` are compared on.
name: fast_target
seed: 1
duration_s: 900
target:
  speed_schedule:
    - {until_s: 900, speed_mps: 7}
balloons: {count: 5, random: true}
uavs:
  - {id: uav1, role: grabber, start_m: [-3, -3]}
  - {id: uav2, role: grabber, start_m: [3, -3]}
  - {id: uav3, role: popper, start_m: [0, 3]}
randomize:
  target.speed_schedule: {slow_mps: [6, 8], switch_s: 900}
