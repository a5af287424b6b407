# expect: C001 10:43
yori: 1
kind: recipe
name: broken
steps:
  - parallel:
      left:
        - tool_change: {arm: left, tool: tongs}
      right:
        - tool_change: {arm: right, tool: tongs}
