# expect: R001 7:52
yori: 1
kind: recipe
name: broken
steps:
  - tool_change: {arm: left, tool: fry_basket}
  - transport: {arm: left, object: fry_basket, to: deep_fryer.basket_mont}
