yori: 1
kind: recipe
name: mpc_toss
description: A toss tracked by the jerk-optimised MPC (controller mpc) instead of impedance.
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:  # the waist stays, as measured (a top-level tool_change now also takes a pre-grasp clear of the pedestal)
      left:
        - tool_change: {arm: left, tool: fry_basket}
  - toss: {arm: left, object: fry_basket, amplitude: 2 cm, frequency: 1.5 Hz, cycles: 3, controller: mpc}
    name: toss under MPC
