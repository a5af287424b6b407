# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Spicy Fried Chicken (seed Fig. 3.1): breaded chicken fried in the basket, then seasoned with
# chili, cajun spice and salt from the dispenser while the left arm tosses compliantly.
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
        - use: motions/wear_tool.yaml
          with: {arm: left, tool: fry_basket}
      right:
        - use: motions/pick_with_tool.yaml
          with: {arm: right, tool: tongs, object: chicken, at: shelf.slot_3}
  - transport: {arm: right, object: chicken, to: fry_basket}
  - release: {arm: right, object: chicken}
  - tool_change: {arm: right, tool: none}
  - wait: {until: deep_fryer.at_temperature, timeout: 900 s}
  - use: motions/basket_in.yaml
    with: {arm: left, basket: fry_basket, device: deep_fryer, time: "${fry_time}"}
  - use: motions/basket_out.yaml
    with: {arm: left, basket: fry_basket, device: deep_fryer, timeout: 900 s}
  - use: motions/season_toss.yaml
    with: {arm: left, container: fry_basket, spice: chili_powder, amount: "${heat_level}",
           cycles: 6}
    retry: 1
  - use: motions/season_toss.yaml
    with: {arm: left, container: fry_basket, spice: cajun_seasoning, amount: 2 g,
           amplitude: 3 cm, frequency: 2.5 Hz}
  - dispense: {spice: salt, amount: 1 g, arm: left, container: fry_basket,
               at: spice_dispenser.outlet}
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - pour: {arm: left, object: fry_basket, into: plate_1, angle: 120 deg}
  - use: motions/park_tool.yaml
    with: {arm: left, tool: fry_basket, at: tool_rack.fry_basket}
  - appliance: {device: deep_fryer, command: "off"}
  - appliance: {device: trolley, command: advance}
