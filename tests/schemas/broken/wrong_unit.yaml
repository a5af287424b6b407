# expect: U002 6:51
yori: 1
kind: recipe
name: broken
steps:
  - wait: {until: deep_fryer.timer_done, timeout: 30 cm}
