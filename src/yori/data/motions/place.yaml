# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: place
description: Carry the held object to a frame and release it there.
params:
  arm: {description: "Arm holding the object."}
  object: {description: "Held object."}
  at: {description: "Target frame."}
steps:
  - transport: {arm: "${arm}", object: "${object}", to: "${at}"}
  - release: {arm: "${arm}", object: "${object}", at: "${at}"}
