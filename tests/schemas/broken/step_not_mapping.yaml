# expect: S003 6:5
yori: 1
kind: recipe
name: broken
steps:
  - move
