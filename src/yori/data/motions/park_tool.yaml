# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: park_tool
description: Carry the worn tool to a frame and detach it there (leaves the arm bare).
params:
  arm: {description: "Arm wearing the tool."}
  tool: {description: "The worn tool."}
  at: {description: "Frame to leave it at (a mount or its rack holder)."}
steps:
  - transport: {arm: "${arm}", object: "${tool}", to: "${at}"}
  - tool_change: {arm: "${arm}", tool: none, at: "${at}"}
