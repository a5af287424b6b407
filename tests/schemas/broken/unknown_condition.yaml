# expect: R011 6:19
yori: 1
kind: recipe
name: broken
steps:
  - wait: {until: deep_fryer.timer_dne, timeout: 10 s}
