# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: lower_basket
description: Lower the seated basket into the oil or water bath and start the cooking timer.
params:
  device: {description: "Appliance with a basket lift (deep_fryer, pasta_cooker)."}
  time: {description: "Cooking time, e.g. 240 s."}
steps:
  - appliance: {device: "${device}", command: lower_basket}
  - wait: {until: "${device}.basket_down", timeout: 15 s}
  - appliance: {device: "${device}", command: start_timer, duration: "${time}"}
