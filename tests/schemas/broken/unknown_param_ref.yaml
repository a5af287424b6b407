# expect: R008 7:62
yori: 1
kind: recipe
name: broken
params: {fry_temp: 180 degC}
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: "${fry_tmp}"}
