# yaml-language-server: $schema=../../schemas/json/kitchen.schema.json
# The default YORI cooking cell (seed Fig. 3.2/3.3): the dual-arm robot in the middle of a ring
# of ten modular units. All numbers are SI (m, rad, kg). Dimensions are assumptions sized for the
# robot's reach (src/yori/models/yori_kitchen/README.md says where each comes from).
yori: 1
kind: kitchen
name: yori_cell
description: Ring of modules around the robot; front = induction cooktop, left = fryer side.
robot:
  position: [0.0, 0.0, 1.25]
  yaw: 0.0
ring:
  radius: 0.68        # waist axis -> module front edges (clear of the arms at home)
  count: 10           # 36 deg spacing; 0.40 m wide modules just fit at this radius
  start: 0.0
modules:
  - name: cooktop
    type: induction_cooktop
    bus_id: 9
    pose: {ring: 0}
    size: [0.45, 0.40, 0.82]
    frames:
      - {name: pan_mount, kind: mount, position: [0.20, 0.0, 0.82], description: "induction zone centre, pan bottom"}
      - {name: sweep_start, kind: work, position: [0.20, 0.06, 0.88], description: "squeegee start over the pan"}
      - {name: catch_zone, kind: work, position: [0.02, -0.25, 1.15], description: "receive: centre of the catch envelope, in front of the right arm (boxes thrown over the cooktop)"}
      - {name: steak_spot, kind: drop, position: [0.095, 0.0, 0.91], description: "where food is let go over the pan on its mount: 10.5 cm in from the pan centre (robot side, by the handle), just above the pan top and handle, leaving the fryer-side half free for a squeegee stroke (the simulated pan is a solid disc, so food in it lies 4.5 cm higher than planned and a squeegee landing on it jams the held pan: docs/limitations.md)"}
      - {name: squeegee_wait, kind: work, position: [0.20, -0.05, 1.15], description: "the squeegee arm waits here, high over the pan, before a sweep (its way down to the pan then stays clear of the arm holding the pan; straight from ready its forearm sweeps through the held pan)"}
      - {name: sweep_end, kind: work, position: [0.20, 0.15, 0.88], description: "a sweep in the pan strokes toward here (the pan's fryer-side rim)"}
      - {name: pan_lift, kind: work, position: [0.20, 0.0, 1.00], description: "a held pan raised straight up off the induction zone, its bottom 18 cm over the mount: from here it crosses to the dispenser clear of the fry basket's handle on the deep fryer beside it"}
  - name: deep_fryer
    type: deep_fryer
    bus_id: 6
    pose: {ring: 1}
    size: [0.45, 0.40, 0.765]   # vat floor top at 0.78 = the basket seat
    frames:
      - {name: basket_mount, kind: mount, position: [0.22, 0.0, 0.78], description: "basket seat on the vat floor"}
      - {name: drop, kind: drop, position: [0.22, 0.0, 1.10], description: "release point above the vat"}
      - {name: lift_out, kind: work, position: [-0.06, 0.06, 0.90], description: "basket waypoint in front of the vat, under the drop point's height"}
      - {name: basket_carry, kind: work, position: [0.0, 0.0, 1.05], description: "held basket above the vat's front edge: a waist turn from here carries it over the shelf and rack to the trolley (from the ready pose the held basket sweeps into the dispenser head during the turn)"}
  - name: pasta_cooker
    type: pasta_cooker
    bus_id: 7
    pose: {ring: 9}
    size: [0.45, 0.40, 0.765]   # vat floor top at 0.78 = the basket seat
    frames:
      - {name: basket_mount, kind: mount, position: [0.22, 0.0, 0.78], description: "basket seat in the water bath"}
      - {name: drop, kind: drop, position: [0.22, 0.0, 1.10], description: "release point above the bath"}
  - name: spice_dispenser
    type: spice_dispenser
    bus_id: 8
    pose: {ring: 2}
    size: [0.45, 0.40, 0.80]
    frames:
      - {name: outlet, kind: outlet, position: [0.20, 0.0, 1.12], description: "hold a container's base here (the nozzles 0.16 m above: a low container such as the basket; a tall one has its own outlet frame)"}
      - {name: tray, kind: slot, position: [0.20, 0.0, 0.80], description: "drip tray under the outlet"}
      - {name: pan_face, kind: work, position: [0.0, -0.20, 1.15], description: "empty-arm waypoint at the dispenser's fryer-side front corner: a block starting here turns the waist to 60 deg, from where the left arm takes the pan off the cooktop and holds it under the nozzles"}
      - {name: pan_outlet, kind: outlet, position: [0.20, 0.04, 1.05], description: "hold a pan here (its bottom; lower than outlet: the pan's 0.30 m handle keeps the arm stretched); the left arm at waist 60 deg holds it ~8 cm toward the fryer side, its centre under nozzle_0"}
      - {name: pan_side, kind: work, position: [0.211, 0.123, 1.06], approach: [0.175, 0.985, 0.0], description: "waypoint for a held pan leaving the outlet toward the shelf side (past the head); approach sets the pan's yaw"}
      - {name: pan_carry, kind: work, position: [0.27, 0.29, 1.12], approach: [-0.213, 0.977, 0.0], description: "held pan, stretched out and high beside the dispenser: the waist turn to the trolley sweeps it over the shelf, rack and trolley box"}
      - {name: squeegee_face, kind: work, position: [-0.235, -0.063, 1.05], description: "right-arm waypoint close in front of the chest at the dispenser's bearing: a block whose right branch starts here keeps the waist at 60 deg (with the left arm at pan_face), and a squeegee held here clears the modules in a waist turn; on the way to cooktop.squeegee_wait it keeps the forearm off the pan the left arm holds"}
      - {name: pot_approach, kind: work, position: [-0.06, 0.08, 1.00], description: "waypoint in front of the dispenser for a held pot (its rim clear of the head): the pot goes in level from here to pot_outlet"}
      - {name: pot_outlet, kind: outlet, position: [0.20, 0.0, 1.08], description: "hold a tall container (the pot) here: its rim 4 cm under the nozzles (4 cm lower than outlet, where the 16 cm pot's rim would touch them)"}
      - {name: pot_clear, kind: work, position: [-0.06, 0.20, 1.04], description: "where a held pot leaves the dispenser from, to the dispenser's left: a waist turn to the mixer stops the pot short of the salamander"}
  - name: rotating_pot
    type: rotating_pot
    bus_id: 2
    pose: {ring: 8}
    size: [0.45, 0.40, 0.74]
    frames:
      - {name: mount, kind: mount, position: [0.22, 0.0, 0.80], description: "top of the rotating plate, pot bottom"}
      - {name: drop, kind: drop, position: [0.22, 0.0, 1.12], description: "release point above the pot"}
      - {name: hand_rest, kind: work, position: [-0.06, 0.25, 1.10], description: "where an empty left hand waits beside the mixer while the right arm works at the oven: a block starting here turns the waist to -80 deg, between mixer and oven, from where the right arm pushes the tray straight into the cavity (from the oven's own bearing its path arcs into the cavity top; at -90 deg its forearm grazes the side wall)"}
      - {name: pot_carry, kind: work, position: [0.02, 0.10, 1.04], description: "waypoint in front of the mixer for the held pot, level, low and near the chest: from here a waist turn carries it clear of the modules (the ready pose holds a pot 0.88 m out, tilted 30 deg, and a turn sweeps it through the dispenser head, the pasta cooker or the oven)"}
  - name: shelf
    type: storage_shelf
    bus_id: 1
    pose: {ring: 3}
    size: [0.45, 0.40, 0.86]
    frames:
      - {name: slot_1, kind: slot, position: [0.11, 0.10, 0.86]}
      - {name: slot_2, kind: slot, position: [0.11, -0.10, 0.86]}
      - {name: slot_3, kind: slot, position: [0.335, 0.10, 1.06]}
      - {name: slot_4, kind: slot, position: [0.335, -0.10, 1.06]}
  - name: oven
    type: convection_oven
    bus_id: 4
    pose: {ring: 7}
    size: [0.45, 0.40, 0.78]
    frames:
      - {name: tray_slot, kind: slot, position: [0.22, 0.0, 0.80], tilt: 1.5708, description: "cavity floor, tray pushed in from the front"}
      - {name: tray_front, kind: work, position: [-0.10, 0.0, 0.86], description: "waypoint in front of the cavity opening, under the salamander, for the tray going in or out (with the waist at -80 deg, see rotating_pot.hand_rest)"}
      - {name: tray_out, kind: work, position: [-0.135, 0.20, 0.92], description: "waypoint in front of the oven's mixer-side corner for the tray taken out (the same place relative to the chest as trolley.tray_carry): a waist turn to the trolley carries it clear of the modules; from tray_front the turn needs a tuck that shakes the wrist roll 0.3 rad"}
  - name: salamander
    type: salamander_broiler
    bus_id: 5
    pose: {ring: 7, z: 1.10}
    size: [0.45, 0.40, 0.30]
    frames:
      - {name: grill, kind: work, position: [0.20, 0.0, 0.02], tilt: 1.5708, description: "grill plate under the top heater"}
  - name: tool_rack
    type: tool_rack
    bus_id: 11
    pose: {ring: 4}
    size: [0.50, 0.40, 0.86]
    step_depth: 0.30
    frames:
      - {name: tongs, kind: tool, position: [0.14, 0.13, 0.86]}
      - {name: spatula, kind: tool, position: [0.14, 0.0, 0.86]}
      - {name: squeegee, kind: tool, position: [0.14, -0.13, 0.86]}
      - {name: fry_basket, kind: tool, position: [0.40, 0.10, 1.0]}
      - {name: pasta_basket, kind: tool, position: [0.40, -0.10, 1.0]}
  - name: processor
    type: food_processor
    bus_id: 10
    pose: {ring: 6}
    size: [0.45, 0.40, 0.80]
    frames:
      - {name: chamber, kind: drop, position: [0.15, 0.0, 1.05], description: "release point above the dicing chamber"}
  - name: trolley
    type: dish_trolley
    bus_id: 3
    pose: {ring: 5}
    size: [0.45, 0.40, 0.86]
    frames:
      - {name: plate_1, kind: slot, position: [0.11, 0.10, 0.86]}
      - {name: plate_2, kind: slot, position: [0.11, -0.10, 0.86]}
      - {name: tray, kind: slot, position: [0.345, 0.10, 1.0]}
      - {name: box, kind: slot, position: [0.345, -0.10, 1.0]}
      - {name: tray_carry, kind: work, position: [-0.14, 0.22, 0.92], description: "waypoint in front of the processor side for the held tray: a waist turn to the oven brings it before the cavity"}
      - {name: tray_pour, kind: work, position: [0.345, 0.10, 1.25], description: "waypoint for a held pot high above the tray, before it pours into the tray (a direct move from the chest sweeps the pot through the box beside the tray)"}
      - {name: pot_return, kind: work, position: [-0.105, -0.232, 1.04], description: "waypoint in front of the trolley for the held pot after it poured: a waist turn back to the mixer carries it clear of the modules"}
      - {name: pour_approach, kind: work, position: [-0.05, -0.15, 1.0], description: "waypoint in front of the trolley for a held container before it pours onto a plate"}
      - {name: basket_return, kind: work, position: [0.10, -0.20, 1.00], description: "held basket above the trolley's rack-side edge after it poured: a waist turn from here carries it back over the rack, shelf and dispenser to the fryer (from the ready pose the basket sweeps into the squeegee on the rack)"}
      - {name: pan_side, kind: work, position: [0.146, -0.398, 1.116], approach: [0.573, 0.82, 0.0], description: "held pan beside the trolley (rack side) after the turn, before it pours onto plate_2 (clear of the box)"}
      - {name: pan_pour, kind: work, position: [0.11, -0.10, 0.84], approach: [0.273, 0.962, 0.0], description: "pour target of a held pan over plate_2: the pour holds the pan bottom POUR_HEIGHT (0.18 m) above it, 1.02 m, as high as the left arm holds the pan there; approach sets the pan's yaw the arm can hold"}
tools:
  # The baskets live on their appliances' lifts (a tool is parked back at its `at:` frame).
  - {name: fry_basket, type: fry_basket, mass: 0.6, size: [0.16, 0.17, 0.10], at: deep_fryer.basket_mount,
     material: {name: stainless_steel, friction: 0.4}, grasp: {position: [-0.20, 0.0, 0.17], tilt: 1.5708}}
  - {name: pasta_basket, type: fry_basket, mass: 0.6, size: [0.16, 0.17, 0.10], at: pasta_cooker.basket_mount,
     material: {name: stainless_steel, friction: 0.4}, grasp: {position: [-0.20, 0.0, 0.17], tilt: 1.5708}}
  # The pan is light (0.8 kg) and gripped along its handle, 26 deg below horizontal: the wrist
  # pitch's continuous rating and the pour about the handle (docs/limitations.md, items 9 and 11).
  - {name: induction_pan, type: induction_pan, mass: 0.8, size: [0.26, 0.26, 0.05], at: cooktop.pan_mount,
     material: {name: stainless_steel, friction: 0.4}, grasp: {position: [-0.30, 0.0, 0.06], approach: [0.899, 0.0, -0.438]}}
  - {name: pot, type: pot, mass: 1.0, size: [0.22, 0.22, 0.16], at: rotating_pot.mount,
     material: {name: stainless_steel, friction: 0.4}, grasp: {position: [-0.19, 0.0, 0.14]}}
  - {name: tongs, type: tongs, mass: 0.25, size: [0.24, 0.04, 0.03], at: tool_rack.tongs, tip: [0.12, 0.0, 0.015],
     material: {name: stainless_steel, friction: 0.4}, grasp: {position: [-0.09, 0.0, 0.03]}}
  - {name: spatula, type: spatula, mass: 0.2, size: [0.28, 0.08, 0.02], at: tool_rack.spatula, tip: [0.14, 0.0, 0.01],
     material: {name: nylon, friction: 0.3}, grasp: {position: [-0.11, 0.0, 0.02]}}
  - {name: squeegee, type: squeegee, mass: 0.25, size: [0.22, 0.12, 0.04], at: tool_rack.squeegee, tip: [0.10, 0.0, 0.0],
     material: {name: silicone, friction: 0.8}, grasp: {position: [-0.09, 0.0, 0.04]}}
objects:
  - {name: fries, type: food, mass: 0.15, size: [0.10, 0.10, 0.05], at: shelf.slot_1, material: {name: paper_tray, smdra: cardboard}}
  - {name: steak, type: food, mass: 0.25, size: [0.12, 0.08, 0.025], at: shelf.slot_2, material: {name: raw_beef, smdra: rubber}}
  - {name: chicken, type: food, mass: 0.2, size: [0.10, 0.08, 0.05], at: shelf.slot_3, material: {name: breaded_chicken, friction: 0.7}}
  - {name: penne, type: food, mass: 0.12, size: [0.10, 0.10, 0.05], at: shelf.slot_4, material: {name: paper_cup, friction: 0.45}}
  - {name: plate_1, type: plate, shape: cylinder, mass: 0.35, size: [0.18, 0.18, 0.02], at: trolley.plate_1, material: {name: ceramic, friction: 0.5}}
  - {name: plate_2, type: plate, shape: cylinder, mass: 0.35, size: [0.18, 0.18, 0.02], at: trolley.plate_2, material: {name: ceramic, friction: 0.5}}
  - {name: brownie_tray, type: tray, mass: 0.4, size: [0.20, 0.15, 0.03], at: trolley.tray, material: {name: aluminium, smdra: stainless_steel}}
  - {name: box, type: box, mass: 0.2, size: [0.12, 0.12, 0.12], at: trolley.box, material: {smdra: cardboard}}
