# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Steak Frites (seed chapter 3, Fig. 3.7): fries into the fry basket, basket into the deep
# fryer, steak seared on the induction pan while the fries cook, fries seasoned under the spice
# dispenser with a compliant toss, the dual-arm squeegee sweep of the steak in the pan (pan arm
# stiff, squeegee arm compliant), plating on the dish trolley, and the trolley presenting it.
#
# Who works where: the left arm does the cooking (shelf, fryer, dispenser and the pan are on its
# side); the right arm wears the squeegee for the sweep. Each place an arm works at is a
# `parallel` block: the waist turns once to face it and stays put while the arm works there
# (the pattern of spicy_fried_chicken.yaml).
#
# Choreography changed from the seed's version, to fit plan-time collision checking:
# - The steak is picked with the bare gripper and let go over the pan on the cooktop (the tool
#   changer latches one body per arm: tongs-then-grasp is not modelled). Food let go above a
#   container rests in it (and moves with it).
# - The fries (one rigid paper tray in the model) are poured symbolically over the basket on the
#   fryer lift and let go into it (the chicken's drop), so they go into the oil with the basket;
#   the tray is not put back on the shelf (it would take the fries with it). The pour takes 3 s
#   (2 s jerks the wrist roll past its limit).
# - The basket waits for the fries on the fryer lift (seed: the left arm wears it first).
# - The sweep is done in the pan, not across the ring onto the plate: the plates live on the
#   trolley, behind the robot, out of the squeegee arm's reach while the pan arm holds the pan.
#   The steak is let go at cooktop.steak_spot (10.5 cm in from the pan centre) and the right arm
#   strokes the squeegee (compliant, 6 N, 3 x 10 cm) over the free half of the pan toward
#   cooktop.sweep_end: in the MuJoCo scene the pan is a solid cylinder, so the steak lies 4.5 cm
#   above where the belief puts it, and a squeegee landing on it jams the held pan (left wrist
#   pitch 10.75 N m > 10.5 in the first physics run); see /work/notes/blockers.md.
#   The squeegee arm waits at ready while the left arm takes the pan, then goes to
#   cooktop.squeegee_wait (high over the pan) through spice_dispenser.squeegee_face (a first place
#   at the dispenser's bearing, so the block's waist stays at 60 deg): straight from ready its
#   forearm sweeps through the held pan (plan-time checks do not test one arm against the other
#   arm's load). After the sweep the pan waits 1.5 s for the squeegee to lift off.
#   The left arm takes the pan at the pasta dish's 60 deg waist angle (spice_dispenser.pan_face)
#   while the squeegee arm (after 3.6 s still, so the waist turn has settled) goes over it.
# - Plating (changed in session 4): the pan tipped about its handle (a 5-DoF arm holding it on
#   its 0.30 m handle) pours ~0.2 m sideways of its centre, and no pan pose the left arm reaches
#   over the trolley puts that rim over plate_2 (the steak slid onto the floor). So after the
#   sweep the squeegee rises off the pan and the pan is parked back on the cooktop from the
#   sweep's waist angle (`waist: keep`: no turn with the pan held), the squeegee goes back to
#   the rack, and the left arm lifts the steak out of the pan with the bare gripper (as it put
#   it in) and lets it go on the fries on plate_2 (`release at: plate_2`: on top of what is in
#   it).
# - Both fries and steak go onto plate_2 (the left arm's side of the trolley), not plate_1.
# - The basket turns to the trolley from deep_fryer.basket_carry and back from
#   trolley.basket_return (frames added for this dish: from the ready pose the held basket
#   sweeps into the dispenser head / the rack's squeegee during the turn), and is parked back on
#   the fryer lift before the left arm takes the pan.
# - The pan's grasp axis points along its handle, 26 deg below horizontal (layout, shared with
#   the pasta dish).
# Passes every level of the check ladder, physics included (tests/test_dishes_physics.py).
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
  #    The right branch names no place, so the left arm's first stop alone sets the waist (60 deg).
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
        - move: {arm: right, to: spice_dispenser.squeegee_face}
          name: squeegee close in front of the chest (clear of the modules for the turn)
    name: squeegee off the pan
  - parallel:
      waist: keep
      left:
        - tool_change: {arm: left, tool: none, at: cooktop.pan_mount}
          name: pan back on the cooktop
    name: pan down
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
