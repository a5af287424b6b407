# expect: R011 6:46
yori: 1
kind: recipe
name: broken
steps:
  - appliance: {device: deep_fryer, command: heta, setpoint: 180 degC}
