# expect: R003 6:36
yori: 1
kind: recipe
name: broken
steps:
  - tool_change: {arm: left, tool: tong}
