# tower_long: bench/mapper's building-scale run (issue 17: at least 8,000 keyframes). tower's five floors of twelve
# rooms, driven with keyframes 0.9 m apart and each floor's rooms revisited ten times after the first tour, so that
# most of the drive is over ground already mapped, as a robot patrolling a building would drive.
name: tower_long
seed: 23
building: {yaw_deg: -35}
floors:
  - &floor
    height: 3.2
    generate: {length: 40, corridor_width: 2.4, depth: [5.0, 5.0], rooms: [6, 6], room_width: [3.0, 7], inner_doors: 0.25}
  - *floor
  - *floor
  - *floor
  - *floor
trajectory: {revisits: 10, keyframe_distance: 0.9, keyframe_angle_deg: 40}
