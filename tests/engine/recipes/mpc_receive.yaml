yori: 1
kind: recipe
name: receive_box_mpc
description: Catch a thrown box, the intercept approach tracked by the jerk-optimised MPC.
kitchen: kitchens/yori_cell.yaml
steps:
  - receive: {arm: right, object: box, catch_zone: cooktop.catch_zone, radius: 10 cm,
              policy: mpc, controller: mpc, stiffness: soft, hold: 1 s}
    name: catch the box
