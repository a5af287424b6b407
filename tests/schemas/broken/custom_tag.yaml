# expect: L006 6:22
yori: 1
kind: recipe
name: broken
steps:
  - wait: {duration: !secs 3}
