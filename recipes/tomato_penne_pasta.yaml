# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Tomato Penne Pasta (seed Fig. 3.1): penne boiled in the pasta cooker's basket, the tomato
# sauce seasoned under the dispenser and mixed in the rotating pot, poured into the induction
# pan, the drained pasta poured into the sauce, the pan tossed, the pasta plated on the trolley.
# The left arm handles the penne and the pan, the right arm the pot and the pasta basket; each
# place an arm works at is a `parallel` block (one waist turn). Where it departs from the seed's
# choreography, and why: docs/limitations.md.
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
  - appliance: {device: cooktop, command: hold, setpoint: "${sauce_temp}"}
  - appliance: {device: trolley, command: home}

  # Penne into the basket on the pasta cooker's lift.
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: penne, at: shelf.slot_4}
        - move: {arm: left, pose: ready}
          name: penne in front of the chest (clear of the modules for the turn)
    name: fetch the penne
  - parallel:
      left:
        - transport: {arm: left, object: penne, to: pasta_cooker.drop}
        - pour: {arm: left, object: penne, into: pasta_basket, angle: 140 deg}
        - release: {arm: left, object: penne}
          name: let the cup of penne go into the basket
        - move: {arm: left, pose: ready}
    name: penne into the pasta basket
  - wait: {until: pasta_cooker.boiling, timeout: 1200 s}
  - use: motions/lower_basket.yaml
    with: {device: pasta_cooker, time: "${boil_time}"}
    name: basket into the water

  # Sauce while the pasta boils: the left arm takes the sauce pot to the dispenser (oregano,
  # salt), sets it back on the mixer, the pot spins to mix it, and the right arm pours it into
  # the pan (the pot, the pasta cooker and the cooktop are on its side).
  - parallel:
      left:
        - tool_change: {arm: left, tool: pot}
          name: take the sauce pot off the mixer
        - transport: {arm: left, object: pot, to: rotating_pot.pot_carry}
          name: pot level in front of the mixer (clear of the modules for the turn)
    name: fetch the sauce pot
  - parallel:
      left:
        - transport: {arm: left, object: pot, to: spice_dispenser.pot_approach}
        - dispense: {spice: oregano, amount: 1 g, arm: left, container: pot,
                     at: spice_dispenser.pot_outlet}
          timeout: 30 s
        - dispense: {spice: salt, amount: 2 g, arm: left, container: pot,
                     at: spice_dispenser.pot_outlet}
          timeout: 30 s
        - transport: {arm: left, object: pot, to: spice_dispenser.pot_clear}
          name: pot out from under the head (clear of the salamander for the turn)
    name: season the sauce under the dispenser
  - parallel:
      left:
        - use: motions/park_tool.yaml
          with: {arm: left, tool: pot, at: rotating_pot.mount}
        - move: {arm: left, pose: ready}
    name: sauce pot back onto the mixer
  - appliance: {device: rotating_pot, command: spin, speed: "${mix_speed}", duration: 60 s}
  - wait: {until: rotating_pot.spin_done, timeout: 120 s}
  - parallel:
      right:
        - move: {arm: right, to: pasta_cooker.drop}
          name: empty arm by the pasta cooker (the waist faces the pot and the cooktop)
        - tool_change: {arm: right, tool: pot}
        - pour: {arm: right, object: pot, into: induction_pan, angle: 110 deg, duration: 4 s}
        - use: motions/park_tool.yaml
          with: {arm: right, tool: pot, at: rotating_pot.mount}
    name: sauce into the pan

  # Pasta out, drained, into the sauce.
  - parallel:
      right:
        - use: motions/basket_out.yaml
          with: {arm: right, basket: pasta_basket, device: pasta_cooker, timeout: 900 s}
        - pour: {arm: right, object: pasta_basket, into: induction_pan, angle: 130 deg}
        - use: motions/park_tool.yaml
          with: {arm: right, tool: pasta_basket, at: pasta_cooker.basket_mount}
        - move: {arm: right, pose: stow}
          name: right arm stowed (out of the way of the pan's way from the cooktop to the dispenser)
    name: pasta into the sauce

  # The left arm takes the pan (sauce + pasta) off the cooktop, tosses it and lifts it out
  # beside the dispenser, high, for the turn to the trolley.
  - parallel:
      left:
        - move: {arm: left, to: spice_dispenser.pan_face}
          name: empty arm by the dispenser (the waist faces cooktop and dispenser)
        - tool_change: {arm: left, tool: induction_pan}
        - toss: {arm: left, object: induction_pan, amplitude: 2 cm, frequency: 1.4 Hz, cycles: 4,
                 stiffness: soft}
          name: toss the pasta through the sauce (compliant)
        - tool_change: {arm: left, tool: none, at: cooktop.pan_mount}
          name: pan back on the cooktop
    name: toss the pasta in the pan

  # Plating: the left arm lifts the pasta out of the pan and lets it go on plate_2.
  - parallel:
      left:
        - grasp: {arm: left, object: penne}
          name: take the pasta out of the pan
        - move: {arm: left, pose: ready}
          name: pasta in front of the chest (clear of the modules for the turn)
    name: pasta out of the pan
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - parallel:
      left:
        - transport: {arm: left, object: penne, to: trolley.pour_approach}
        - release: {arm: left, object: penne, at: plate_2}
          name: pasta onto plate_2
        - move: {arm: left, pose: ready}
    name: pasta onto the plate
  - appliance: {device: cooktop, command: "off"}
  - appliance: {device: pasta_cooker, command: "off"}
  - appliance: {device: trolley, command: advance}
