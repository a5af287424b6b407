# expect: R004 6:25
yori: 1
kind: recipe
name: broken
steps:
  - appliance: {device: deep_fyer, command: heat, setpoint: 180 degC}
