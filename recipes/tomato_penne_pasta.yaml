# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Tomato Penne Pasta (seed Fig. 3.1): penne boiled in the pasta cooker's basket, the tomato
# sauce seasoned and mixed in the rotating pot, warmed in the induction pan, the pasta tossed
# through it in the pan and poured onto the plate.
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
  - parallel:
      left:
        - use: motions/wear_tool.yaml
          with: {arm: left, tool: pasta_basket}
      right:
        - use: motions/pick.yaml
          with: {arm: right, object: penne, at: shelf.slot_4}
  - pour: {arm: right, object: penne, into: pasta_basket, angle: 140 deg}
  - release: {arm: right, object: penne, at: shelf.slot_4}
  - wait: {until: pasta_cooker.boiling, timeout: 1200 s}
  - use: motions/basket_in.yaml
    with: {arm: left, basket: pasta_basket, device: pasta_cooker, time: "${boil_time}"}

  # Sauce while the pasta boils: the pot goes under the dispenser, then spins to mix.
  - tool_change: {arm: right, tool: pot}
  - transport: {arm: right, object: pot, to: spice_dispenser.outlet}
  - dispense: {spice: oregano, amount: 1 g, arm: right, container: pot}
  - dispense: {spice: salt, amount: 2 g, arm: right, container: pot}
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
  - use: motions/basket_out.yaml
    with: {arm: left, basket: pasta_basket, device: pasta_cooker, timeout: 900 s}
  - pour: {arm: left, object: pasta_basket, into: induction_pan, angle: 130 deg}
  - use: motions/park_tool.yaml
    with: {arm: left, tool: pasta_basket, at: tool_rack.pasta_basket}
  - tool_change: {arm: left, tool: induction_pan}
  - toss: {arm: left, object: induction_pan, amplitude: 3 cm, frequency: 1.5 Hz, cycles: 4,
           stiffness: soft}
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - pour: {arm: left, object: induction_pan, into: plate_1, angle: 100 deg, duration: 3 s}
  - use: motions/park_tool.yaml
    with: {arm: left, tool: induction_pan, at: cooktop.pan_mount}
  - appliance: {device: cooktop, command: "off"}
  - appliance: {device: pasta_cooker, command: "off"}
  - appliance: {device: trolley, command: advance}
