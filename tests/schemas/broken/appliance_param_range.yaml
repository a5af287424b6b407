# expect: R012 6:62
yori: 1
kind: recipe
name: broken
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: 300 degC}
