# Positive recipe of the physics level (tests/engine/test_physics_check.py): like
# recipes/warmup.yaml, with the "stow" pose (clear of the cell) instead of "ready".
yori: 1
kind: recipe
name: physics_ok
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}
    name: preheat fryer
  - move: {arm: left, pose: stow}
  - parallel:
      left:
        - move: {arm: left, pose: home}
      right:
        - move: {arm: right, pose: stow}
    name: swap arms
  - wait: {duration: 0.5 s}
  - move: {arm: right, pose: home}
