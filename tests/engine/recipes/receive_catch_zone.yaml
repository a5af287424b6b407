yori: 1
kind: recipe
name: receive_catch_zone
description: Catch the thrown box at the test kitchen's catch zone.
kitchen: kitchens/catch_cell.yaml
steps:
  - receive: {arm: right, object: box, catch_zone: cooktop.catch_zone, radius: 10 cm, hold: 1 s}
    name: catch the box
