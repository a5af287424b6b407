# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: squeegee_sweep
description: Dual-arm sweep; the left arm holds the pan stiff, the right arm presses the squeegee compliantly.
params:
  pan: {default: induction_pan, description: "The pan."}
  into: {description: "Where the contents go (a plate)."}
  strokes: {default: 3, description: "Number of strokes."}
  press: {default: 5 N, description: "Downward squeegee force."}
steps:
  - parallel:
      left:
        - tool_change: {arm: left, tool: "${pan}"}
        - transport: {arm: left, object: "${pan}", to: "${into}", keep_level: true}
      right:
        - tool_change: {arm: right, tool: squeegee}
  - sweep: {pan_arm: left, squeegee_arm: right, pan: "${pan}",
            squeegee: squeegee, into: "${into}", strokes: "${strokes}", press_force: "${press}"}
    retry: 1
