# expect: U001 8:50
yori: 1
kind: recipe
name: broken
steps:
  - tool_change: {arm: left, tool: fry_basket}
  - toss:
      {arm: left, object: fry_basket, amplitude: 4 cmm, frequency: 2 Hz}
