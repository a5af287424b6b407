# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Spicy Fried Chicken (seed Fig. 3.1): breaded chicken fried in the basket, then seasoned with
# chili, cajun spice and salt from the dispenser while the left arm tosses compliantly, and
# poured onto the plate on the trolley. The left arm does the cooking (shelf, fryer and
# dispenser are on its side); each place it works at is a `parallel` block (one waist turn).
yori: 1
kind: recipe
name: spicy_fried_chicken
description: Fried chicken tossed in a spicy seasoning.
kitchen: kitchens/yori_cell.yaml
params:
  fry_temp: 175 degC
  fry_time: 420 s
  heat_level: 3 g
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: "${fry_temp}"}
  - appliance: {device: trolley, command: home}
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: chicken, at: shelf.slot_3}
        - move: {arm: left, pose: ready}
          name: chicken in front of the chest (clear of the modules for the turn)
    name: fetch the chicken

  # Into the basket on the fryer's lift, then down into the oil.
  - wait: {until: deep_fryer.at_temperature, timeout: 900 s}
  - parallel:
      left:
        - transport: {arm: left, object: chicken, to: deep_fryer.drop}
        - release: {arm: left, object: chicken}
          name: drop the chicken into the basket
    name: chicken into the fry basket
  - use: motions/lower_basket.yaml
    with: {device: deep_fryer, time: "${fry_time}"}
    name: basket into the oil

  # Out of the oil, drained, seasoned under the dispenser with compliant tosses. The fryer and
  # the dispenser are neighbours: one waist angle (set by the empty arm's first stop at the
  # outlet) reaches both, so the basket never swings with the waist near the modules.
  - parallel:
      left:
        - move: {arm: left, to: spice_dispenser.outlet}
          name: empty arm by the dispenser (the waist faces fryer and dispenser)
        - use: motions/basket_out.yaml
          with: {arm: left, basket: fry_basket, device: deep_fryer, timeout: 900 s}
        - transport: {arm: left, object: fry_basket, to: deep_fryer.lift_out}
          name: basket out in front of the vat (under the drop point)
        - use: motions/season_toss.yaml
          with: {arm: left, container: fry_basket, spice: chili_powder, amount: "${heat_level}",
                 cycles: 6}
          retry: 1
        - use: motions/season_toss.yaml
          with: {arm: left, container: fry_basket, spice: cajun_seasoning, amount: 2 g,
                 amplitude: 2 cm, frequency: 1.8 Hz}
        - dispense: {spice: salt, amount: 1 g, arm: left, container: fry_basket,
                     at: spice_dispenser.outlet}
        - transport: {arm: left, object: fry_basket, to: deep_fryer.lift_out}
          name: basket down and out from under the dispenser head
    name: basket out, season and toss
  - parallel:
      left:
        - transport: {arm: left, object: fry_basket, to: deep_fryer.lift_out}
          name: basket in front of the vat (the waist faces the fryer again)
        - move: {arm: left, pose: ready}
          name: basket in front of the chest (clear of the modules for the turn)
    name: basket clear of the dispenser

  # Plating: the basket swings over the processor side to the trolley and pours onto the plate.
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - parallel:
      left:
        - transport: {arm: left, object: fry_basket, to: trolley.pour_approach}
          name: basket in front of the trolley
        - pour: {arm: left, object: fry_basket, into: plate_2, angle: 145 deg}
        - move: {arm: left, pose: ready}
          name: basket back in front of the chest
    name: chicken onto the plate
  # The basket stays in the left hand (docs/limitations.md, item 14).
  - appliance: {device: deep_fryer, command: "off"}
  - appliance: {device: trolley, command: advance}
