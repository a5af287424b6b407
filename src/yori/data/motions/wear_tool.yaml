# yaml-language-server: $schema=../../schemas/json/motion.schema.json
# Attach a tool from wherever it rests (tool rack, fryer, cooktop).
yori: 1
kind: motion
name: wear_tool
description: Put the worn tool back (if any) and attach another tool.
params:
  arm: {description: "Arm that changes its tool (left or right)."}
  tool: {description: "Tool to attach (tongs, squeegee, fry_basket, induction_pan, pot, ...)."}
steps:
  - tool_change: {arm: "${arm}", tool: "${tool}"}
    name: wear ${tool}
    retry: 1
    timeout: 20 s
