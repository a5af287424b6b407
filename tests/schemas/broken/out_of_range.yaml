# expect: U003 7:71
yori: 1
kind: recipe
name: broken
steps:
  - tool_change: {arm: left, tool: fry_basket}
  - toss: {arm: left, object: fry_basket, amplitude: 4 cm, frequency: 50 Hz}
