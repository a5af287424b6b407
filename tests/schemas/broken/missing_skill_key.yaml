# expect: S002 7:11
yori: 1
kind: recipe
name: broken
steps:
  - tool_change: {arm: left, tool: fry_basket}
  - toss: {arm: left, object: fry_basket, frequency: 2 Hz}
