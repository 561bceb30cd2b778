# A closed-able cupboard for the generated homes (pyrobosim location metadata).
cupboard:
  footprint:
    type: box
    dims: [0.8, 0.4]
    height: 1.0
  locations:
    - name: "inside"
      footprint:
        type: parent
        padding: 0.05
  nav_poses:
    - position:  # in front
        x: 0.0
        y: -0.6
      rotation_eul:
        yaw: 1.57
    - position:  # behind
        x: 0.0
        y: 0.6
      rotation_eul:
        yaw: -1.57
  color: [0.45, 0.3, 0.1]
