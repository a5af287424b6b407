# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Steak Frites (seed chapter 3, Fig. 3.7): fries into the fry basket and the deep fryer, the
# steak seared on the induction pan while the fries cook, the fries seasoned under the spice
# dispenser with a compliant toss, the dual-arm squeegee sweep in the pan (pan arm stiff,
# squeegee arm compliant), fries and steak plated on the trolley. The left arm cooks, the right
# arm wears the squeegee; each place an arm works at is a `parallel` block (one waist turn).
# Where it departs from the seed's choreography, and why: docs/limitations.md.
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
  plate: plate_2
steps:
  # 1. Preheat: the appliances work while the arms get ready.
  - appliance: {device: deep_fryer, command: heat, setpoint: "${fry_temp}"}
    name: preheat fryer
  - appliance: {device: cooktop, command: hold, setpoint: "${pan_temp}"}
    name: preheat pan
  - appliance: {device: trolley, command: home}

  # 2. The fries (a paper tray) from the shelf into the basket on the fryer's lift.
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: fries, at: shelf.slot_1}
        - move: {arm: left, pose: ready}
          name: fries in front of the chest (clear of the modules for the turn)
    name: fetch the fries
  - wait: {until: deep_fryer.at_temperature, timeout: 900 s}
  - parallel:
      left:
        - transport: {arm: left, object: fries, to: deep_fryer.drop}
        - pour: {arm: left, object: fries, into: fry_basket, angle: 135 deg, duration: 3 s}
        - release: {arm: left, object: fries}
          name: let the tray of fries go into the basket
        - move: {arm: left, pose: ready}
    name: fries into the fry basket
  - use: motions/lower_basket.yaml
    with: {device: deep_fryer, time: "${fry_time}"}
    name: basket into the oil

  # 3. While the fries cook: the steak onto the hot pan, seared.
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: steak, at: shelf.slot_2}
        - move: {arm: left, pose: ready}
          name: steak in front of the chest (clear of the modules for the turn)
    name: fetch the steak
  - wait: {until: cooktop.at_temperature, timeout: 600 s}
  - parallel:
      left:
        - transport: {arm: left, object: steak, to: cooktop.steak_spot}
        - release: {arm: left, object: steak}
          name: let the steak go into the pan
        - move: {arm: left, pose: ready}
    name: steak onto the pan
  - appliance: {device: cooktop, command: start_timer, duration: "${sear_time}"}
    name: sear the steak

  # 4. Fries out, seasoned under the dispenser, tossed compliantly (left arm soft).
  - parallel:
      left:
        - move: {arm: left, to: spice_dispenser.outlet}
          name: empty arm by the dispenser (the waist faces fryer and dispenser)
        - use: motions/basket_out.yaml
          with: {arm: left, basket: fry_basket, device: deep_fryer, timeout: 600 s}
        - transport: {arm: left, object: fry_basket, to: deep_fryer.lift_out}
          name: basket out in front of the vat
        - use: motions/season_toss.yaml
          with: {arm: left, container: fry_basket, spice: salt, amount: "${salt}"}
          name: salt and toss the fries
          retry: 1
        - dispense: {spice: black_pepper, amount: "${pepper}", arm: left, container: fry_basket,
                     at: spice_dispenser.outlet}
        - transport: {arm: left, object: fry_basket, to: deep_fryer.lift_out}
          name: basket down and out from under the dispenser head
    name: fries out, season and toss
  - parallel:
      left:
        - transport: {arm: left, object: fry_basket, to: deep_fryer.lift_out}
        - transport: {arm: left, object: fry_basket, to: deep_fryer.basket_carry}
          name: basket up above the vat edge (clear of the modules for the turn)
    name: basket clear of the dispenser

  # 5. Fries onto the plate on the trolley, basket back on the fryer lift.
  - wait: {until: trolley.plate_present, timeout: 30 s}
  - parallel:
      left:
        - transport: {arm: left, object: fry_basket, to: trolley.pour_approach}
        - pour: {arm: left, object: fry_basket, into: "${plate}", angle: 140 deg}
        - transport: {arm: left, object: fry_basket, to: trolley.basket_return}
          name: empty basket above the trolley edge (clear of the modules for the turn back)
    name: fries onto the plate
  - parallel:
      left:
        - use: motions/seat_basket.yaml
          with: {arm: left, basket: fry_basket, device: deep_fryer}
        - move: {arm: left, pose: ready}
    name: basket back on the fryer lift

  # 6. The right arm fetches the squeegee from the rack.
  - parallel:
      right:
        - tool_change: {arm: right, tool: squeegee}
        - move: {arm: right, pose: ready}
    name: fetch the squeegee

  # 7. The dual-arm sweep in the pan: pan stiff in the left arm, squeegee compliant in the right.
  #    Both branches' first places (pan_face, squeegee_face) face the dispenser: waist 60 deg.
  - wait: {until: cooktop.timer_done, timeout: 300 s}
  - appliance: {device: cooktop, command: "off"}
  - parallel:
      left:
        - move: {arm: left, to: spice_dispenser.pan_face}
          name: empty arm by the dispenser (the waist faces cooktop and dispenser)
        - tool_change: {arm: left, tool: induction_pan}
      right:
        - wait: {duration: 3.6 s}
          name: squeegee still (at ready) while the left arm takes the pan
        - move: {arm: right, to: spice_dispenser.squeegee_face}
          name: squeegee close in front of the chest (keeps the waist at 60 deg)
        - move: {arm: right, to: cooktop.squeegee_wait}
          name: squeegee high over the pan
    name: take the pan
  - sweep: {pan_arm: left, squeegee_arm: right, pan: induction_pan, squeegee: squeegee,
            into: cooktop.sweep_end, strokes: 3, stroke_length: 10 cm, press_force: 2 N}
    name: sweep the steak in the pan
    timeout: 60 s
  - parallel:
      waist: keep
      right:
        - move: {arm: right, to: cooktop.squeegee_wait}
          name: squeegee up off the pan
    name: squeegee off the pan
  - parallel:
      waist: keep
      left:
        - tool_change: {arm: left, tool: none, at: cooktop.pan_mount}
          name: pan back on the cooktop
        - move: {arm: left, pose: ready}
    name: pan down
  - parallel:
      waist: keep
      right:
        - move: {arm: right, pose: ready}
    name: squeegee in front of the chest
  - parallel:
      right:
        - use: motions/park_tool.yaml
          with: {arm: right, tool: squeegee, at: tool_rack.squeegee}
        - move: {arm: right, pose: ready}
    name: squeegee back on the rack
  - parallel:
      left:
        - grasp: {arm: left, object: steak}
          name: take the seared steak out of the pan
        - move: {arm: left, pose: ready}
          name: steak in front of the chest (clear of the modules for the turn)
    name: steak out of the pan

  # 8. The steak onto the plate on the trolley, the squeegee back on the rack.
  - parallel:
      left:
        - transport: {arm: left, object: steak, to: trolley.pour_approach}
        - release: {arm: left, object: steak, at: "${plate}"}
          name: steak onto the plate
        - move: {arm: left, pose: ready}
    name: steak onto the plate

  # 9. Appliances off, the trolley presents the dish.
  - appliance: {device: deep_fryer, command: "off"}
  - appliance: {device: trolley, command: advance}
