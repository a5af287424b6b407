# expect: L006 6:11
yori: 1
kind: recipe
name: broken
steps:
  - move: !!python/object/apply:os.system ["echo hi"]
