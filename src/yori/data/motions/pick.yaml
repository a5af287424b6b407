# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: pick
description: Move to an object and grasp it with the bare gripper (friction-aware force).
params:
  arm: {description: "Arm that picks."}
  object: {description: "Object to pick."}
  at: {description: "Frame where the object rests."}
steps:
  - move: {arm: "${arm}", to: "${at}"}
  - grasp: {arm: "${arm}", object: "${object}", at: "${at}", force: friction_aware}
