# expect: R010 7:56
yori: 1
kind: recipe
name: broken
steps:
  - use: motions/pick.yaml
    with: {arm: left, object: fries, at: shelf.slot_1, objekt: x}
