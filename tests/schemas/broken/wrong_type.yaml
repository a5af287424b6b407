# expect: S003 6:85
yori: 1
kind: recipe
name: broken
steps:
  - toss: {arm: left, object: fry_basket, amplitude: 4 cm, frequency: 2 Hz, cycles: five}
