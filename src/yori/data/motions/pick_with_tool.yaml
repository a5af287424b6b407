# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: pick_with_tool
description: Wear a grasping tool (tongs, spatula) and pick an object with it.
params:
  arm: {description: "Arm that picks."}
  tool: {default: tongs, description: "Grasping tool to wear."}
  object: {description: "Object to pick."}
  at: {description: "Frame where the object rests."}
steps:
  - tool_change: {arm: "${arm}", tool: "${tool}"}
  - move: {arm: "${arm}", to: "${at}"}
  - grasp: {arm: "${arm}", object: "${object}", at: "${at}", tool: "${tool}", stiffness: soft}
