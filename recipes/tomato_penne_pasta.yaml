# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Tomato Penne Pasta (seed Fig. 3.1): penne boiled in the pasta cooker's basket, the tomato
# sauce seasoned and mixed in the rotating pot, warmed in the induction pan, the pasta tossed
# through it in the pan and poured onto the plate.
#
# Where the arms work: the left arm handles the penne (the shelf is on its side) and the pan;
# the right arm the rotating pot and the pasta basket (the pot and the pasta cooker are on its
# side). Each place an arm works at is a `parallel` block: the waist turns once to face it and
# stays put while the arm works there.

yori: 1
kind: recipe
name: tomato_penne_pasta
description: Penne in a tomato sauce with oregano.
kitchen: kitchens/yori_cell.yaml
params:
  boil_time: 540 s
  sauce_temp: 90 degC
  mix_speed: 40 rpm
steps:
  - appliance: {device: pasta_cooker, command: heat, setpoint: 100 degC}
  - appliance: {device: trolley, command: home}

  # Penne into the basket on the pasta cooker's lift, the cup back on the shelf.
  - use: motions/pick.yaml
    with: {arm: left, object: penne, at: shelf.slot_4}
    name: fetch the penne
  - parallel:
      left:
        - transport: {arm: left, object: penne, to: pasta_cooker.drop}
        - pour: {arm: left, object: penne, into: pasta_basket, angle: 140 deg}
    name: penne into the pasta basket
  - release: {arm: left, object: penne, at: shelf.slot_4}
    name: cup back on the shelf
  - wait: {until: pasta_cooker.boiling, timeout: 1200 s}
  - use: motions/lower_basket.yaml
    with: {device: pasta_cooker, time: "${boil_time}"}
    name: basket into the water

  # Sauce while the pasta boils: the pot goes under the dispenser, then spins to mix.
  - tool_change: {arm: right, tool: pot}
  - parallel:
      right:
        - transport: {arm: right, object: pot, to: spice_dispenser.outlet}
        - dispense: {spice: oregano, amount: 1 g, arm: right, container: pot}
        - dispense: {spice: salt, amount: 2 g, arm: right, container: pot}
    name: season the sauce under the dispenser
  - use: motions/park_tool.yaml
    with: {arm: right, tool: pot, at: rotating_pot.mount}
  - appliance: {device: rotating_pot, command: spin, speed: "${mix_speed}", duration: 60 s}
  - wait: {until: rotating_pot.spin_done, timeout: 120 s}

  # Warm the sauce in the pan.
  - appliance: {device: cooktop, command: hold, setpoint: "${sauce_temp}"}
  - tool_change: {arm: right, tool: pot}
  - pour: {arm: right, object: pot, into: induction_pan, angle: 110 deg, duration: 4 s}
  - use: motions/park_tool.yaml
    with: {arm: right, tool: pot, at: rotating_pot.mount}

  # Pasta out, drained, into the sauce; tossed in the pan; plated.
  - parallel:
      right:
        - use: motions/basket_out.yaml
          with: {arm: right, basket: pasta_basket, device: pasta_cooker, timeout: 900 s}
    name: pasta out
  - parallel:
      right:
        - pour: {arm: right, object: pasta_basket, into: induction_pan, angle: 130 deg}
        - use: motions/park_tool.yaml
          with: {arm: right, tool: pasta_basket, at: pasta_cooker.basket_mount}
    name: pasta into the sauce
  - parallel:
      left:
        - tool_change: {arm: left, tool: induction_pan}
        - toss: {arm: left, object: induction_pan, amplitude: 3 cm, frequency: 1.5 Hz, cycles: 4,
                 stiffness: soft}
    name: toss the pasta in the pan
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - parallel:
      left:
        - transport: {arm: left, object: induction_pan, to: tool_rack.fry_basket}
          name: pan over to the trolley side (by the rack)
        - pour: {arm: left, object: induction_pan, into: plate_1, angle: 100 deg, duration: 3 s}
    name: pasta onto the plate
  - parallel:
      left:
        - use: motions/park_tool.yaml
          with: {arm: left, tool: induction_pan, at: cooktop.pan_mount}
    name: pan back on the cooktop
  - appliance: {device: cooktop, command: "off"}
  - appliance: {device: pasta_cooker, command: "off"}
  - appliance: {device: trolley, command: advance}
