yori: 1
kind: recipe
name: mpc_move
description: Free-space arm motions tracked by the jerk-optimised MPC (controller mpc).
kitchen: kitchens/yori_cell.yaml
timing: min_jerk  # the test's tracking figure is on the quintic (TOPP-RA: limitations.md 15)
steps:
  - move: {arm: right, pose: ready, controller: mpc}
    name: right arm up under MPC
  - move: {arm: right, pose: home, controller: mpc}
    name: right arm back under MPC
