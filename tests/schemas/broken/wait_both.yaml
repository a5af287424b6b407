# expect: S004 6:11
yori: 1
kind: recipe
name: broken
steps:
  - wait: {duration: 3 s, until: deep_fryer.timer_done, timeout: 5 s}
