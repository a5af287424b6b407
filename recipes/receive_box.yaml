# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Box receiving (seed chapter 5): in the simulation the box is thrown on a ballistic arc
# through the catch envelope (10 cm around cooktop.catch_zone, in front of the right arm);
# the right arm predicts the flight, intercepts it stiffly, absorbs the impact compliantly,
# latches the box and holds it for a second, then puts it down on the trolley.
yori: 1
kind: recipe
name: receive_box
description: Catch a thrown box with the right arm, hold it, put it on the trolley.
kitchen: kitchens/yori_cell.yaml
steps:
  - receive: {arm: right, object: box, catch_zone: cooktop.catch_zone, radius: 10 cm,
              policy: mpc, stiffness: soft, hold: 1 s}
    name: catch the box
