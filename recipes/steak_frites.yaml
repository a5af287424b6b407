# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Steak Frites (seed chapter 3, Fig. 3.7): fries into the fry basket, basket into the deep
# fryer, steak seared on the induction pan while the fries cook, fries seasoned under the spice
# dispenser with a compliant toss, the dual-arm squeegee sweep of the steak onto the plate,
# and the dish trolley presenting the plate.
yori: 1
kind: recipe
name: steak_frites
description: Fried potatoes and a seared steak, plated on the dish trolley.
kitchen: kitchens/yori_cell.yaml
params:
  fry_temp: 180 degC
  fry_time: 240 s
  pan_temp: 220 degC
  sear_time: 150 s
  salt: 3 g
  pepper: 1 g
  plate: plate_1
steps:
  # 1. Preheat: the appliances work while the arms get ready.
  - appliance: {device: deep_fryer, command: heat, setpoint: "${fry_temp}"}
    name: preheat fryer
  - appliance: {device: cooktop, command: hold, setpoint: "${pan_temp}"}
    name: preheat pan
  - appliance: {device: trolley, command: home}

  # 2. Left arm wears the fry basket while the right arm picks the fries tray.
  - parallel:
      left:
        - use: motions/wear_tool.yaml
          with: {arm: left, tool: fry_basket}
      right:
        - use: motions/pick.yaml
          with: {arm: right, object: fries, at: shelf.slot_1}
    name: fetch basket and fries

  # 3. Fries into the basket; the empty tray goes back to the shelf.
  - pour: {arm: right, object: fries, into: fry_basket, angle: 135 deg, duration: 2 s}
  - release: {arm: right, object: fries, at: shelf.slot_1}

  # 4. Basket into the hot oil (lowered by the fryer's lift, timer started).
  - wait: {until: deep_fryer.at_temperature, timeout: 900 s}
  - use: motions/basket_in.yaml
    with: {arm: left, basket: fry_basket, device: deep_fryer, time: "${fry_time}"}
    name: basket into the fryer

  # 5. While the fries cook: steak onto the pan with the tongs, seared, tongs back.
  - parallel:
      right:
        - wait: {until: cooktop.at_temperature, timeout: 600 s}
        - use: motions/pick_with_tool.yaml
          with: {arm: right, tool: tongs, object: steak, at: shelf.slot_2}
        - use: motions/place.yaml
          with: {arm: right, object: steak, at: cooktop.pan_mount}
        - appliance: {device: cooktop, command: start_timer, duration: "${sear_time}"}
        - wait: {until: cooktop.timer_done, timeout: 300 s}
        - tool_change: {arm: right, tool: none}
      left:
        - move: {arm: left, pose: ready}
    name: sear the steak

  # 6. Fries out, seasoned under the dispenser, tossed compliantly (left arm soft).
  - use: motions/basket_out.yaml
    with: {arm: left, basket: fry_basket, device: deep_fryer, timeout: 600 s}
  - use: motions/season_toss.yaml
    with: {arm: left, container: fry_basket, spice: salt, amount: "${salt}"}
    name: salt and toss the fries
    retry: 1
    on_failure:
      - move: {arm: left, pose: ready}
  - dispense: {spice: black_pepper, amount: "${pepper}", arm: left, container: fry_basket,
               at: spice_dispenser.outlet}

  # 7. Plating: fries onto the plate on the trolley, basket back to the rack.
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - pour: {arm: left, object: fry_basket, into: "${plate}", angle: 120 deg, duration: 3 s}
  - use: motions/park_tool.yaml
    with: {arm: left, tool: fry_basket, at: tool_rack.fry_basket}

  # 8. The dual-arm sweep: pan stiff in the left arm, squeegee compliant in the right.
  - appliance: {device: cooktop, command: "off"}
  - use: motions/squeegee_sweep.yaml
    with: {into: "${plate}", strokes: 3, press: 6 N}
    name: sweep the steak onto the plate
    timeout: 60 s

  # 9. Tools away, appliances off, the trolley presents the dish.
  - parallel:
      left:
        - use: motions/park_tool.yaml
          with: {arm: left, tool: induction_pan, at: cooktop.pan_mount}
        - move: {arm: left, pose: home}
      right:
        - use: motions/park_tool.yaml
          with: {arm: right, tool: squeegee, at: tool_rack.squeegee}
        - move: {arm: right, pose: home}
  - appliance: {device: deep_fryer, command: "off"}
  - appliance: {device: trolley, command: advance}
