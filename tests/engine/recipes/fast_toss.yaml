yori: 1
kind: recipe
name: fast_toss
description: Negative test -- a 5 Hz, 15 cm toss is beyond the wrist's speed and torque.
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - tool_change: {arm: left, tool: fry_basket}
  - toss: {arm: left, object: fry_basket, amplitude: 15 cm, frequency: 5 Hz, cycles: 3}
    name: toss too fast
