# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: basket_out
description: Wait for the timer, raise the basket, drain it over the bath and take it.
params:
  arm: {description: "Arm that takes the basket."}
  basket: {description: "The basket tool."}
  device: {description: "Appliance holding the basket."}
  timeout: {default: 900 s, description: "How long to wait for the timer at most."}
steps:
  - wait: {until: "${device}.timer_done", timeout: "${timeout}"}
  - appliance: {device: "${device}", command: raise_basket}
  - wait: {until: "${device}.ready", timeout: 15 s}
  - tool_change: {arm: "${arm}", tool: "${basket}"}
  - toss: {arm: "${arm}", object: "${basket}", amplitude: 1 cm, frequency: 1.5 Hz, cycles: 5}
    name: drain ${basket}
