yori: 1
kind: recipe
name: receive_out_of_reach
description: Negative test -- the box is thrown to a point no arm reaches.
kitchen: kitchens/catch_cell.yaml
steps:
  - receive: {arm: right, object: box, catch_zone: cooktop.out_of_reach, radius: 5 cm}
    name: catch far away
