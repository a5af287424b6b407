# Negative recipe of the physics level: the fryer cannot reach 180 degC within 0.5 s, so the
# wait step fails in the simulation (P001 at the wait step, line 11).
yori: 1
kind: recipe
name: wait_timeout
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}
    name: preheat fryer
  - move: {arm: left, pose: stow}
  - wait: {until: deep_fryer.at_temperature, timeout: 0.5 s}
    name: wait for oil
  - move: {arm: left, pose: home}
