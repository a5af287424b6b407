# expect: S007 7:5
yori: 1
kind: recipe
name: broken
steps:
  - move: {arm: left, pose: home}
    toss: {arm: left, object: fry_basket, amplitude: 4 cm, frequency: 2 Hz}
