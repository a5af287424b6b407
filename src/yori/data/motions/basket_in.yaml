# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: basket_in
description: Seat a worn basket in a fryer or pasta cooker, lower it and start the timer.
params:
  arm: {description: "Arm wearing the basket."}
  basket: {description: "The basket tool (fry_basket, pasta_basket)."}
  device: {description: "Appliance with a basket lift (deep_fryer, pasta_cooker)."}
  time: {description: "Cooking time, e.g. 240 s."}
steps:
  - transport: {arm: "${arm}", object: "${basket}", to: "${device}.drop"}
  - transport: {arm: "${arm}", object: "${basket}", to: "${device}.basket_mount", duration: 2 s}
  - tool_change: {arm: "${arm}", tool: none, at: "${device}.basket_mount"}
  - appliance: {device: "${device}", command: lower_basket}
  - wait: {until: "${device}.basket_down", timeout: 15 s}
  - appliance: {device: "${device}", command: start_timer, duration: "${time}"}
