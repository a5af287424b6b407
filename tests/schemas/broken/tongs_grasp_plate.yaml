# expect: C002 7:33
yori: 1
kind: recipe
name: broken
steps:
  - tool_change: {arm: right, tool: tongs}
  - grasp: {arm: right, object: plate_1}
