# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: seat_basket
description: Carry a worn basket over a fryer or pasta cooker, seat it on the basket lift and leave it there.
params:
  arm: {description: "Arm wearing the basket."}
  basket: {description: "The basket tool (fry_basket, pasta_basket)."}
  device: {description: "Appliance with a basket lift (deep_fryer, pasta_cooker)."}
steps:
  - transport: {arm: "${arm}", object: "${basket}", to: "${device}.drop"}
  - transport: {arm: "${arm}", object: "${basket}", to: "${device}.basket_mount", duration: 2 s}
  - tool_change: {arm: "${arm}", tool: none, at: "${device}.basket_mount"}
