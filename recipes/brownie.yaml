# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Brownie (seed Fig. 3.1): batter sweetened under the spice dispenser and mixed in the rotating
# mixer's pot, poured into the tray on the trolley, baked in the convection oven, served on the
# trolley. The left arm does the pot work, the right arm carries the tray; each place an arm
# works at is a `parallel` block (one waist turn before it). Why the waypoint frames are where
# they are: their descriptions (`yori-cli kitchen frames`) and docs/limitations.md.
yori: 1
kind: recipe
name: brownie
description: A chocolate brownie baked in the convection oven.
kitchen: kitchens/yori_cell.yaml
params:
  oven_temp: 175 degC
  bake_time: 25 min
  mix_time: 3 min
  mix_speed: 120 rpm
steps:
  - appliance: {device: oven, command: heat, setpoint: "${oven_temp}"}
  - parallel:
      left:
        - tool_change: {arm: left, tool: pot}
          name: take the pot off the mixer
        - transport: {arm: left, object: pot, to: rotating_pot.pot_carry}
          name: pot level in front of the mixer (clear of the modules for the turn)
    name: fetch the pot

  # Sugar from the dispenser, then back onto the mixer and spin.
  - parallel:
      left:
        - transport: {arm: left, object: pot, to: spice_dispenser.pot_approach}
        - dispense: {spice: sugar, amount: 40 g, arm: left, container: pot,
                     at: spice_dispenser.pot_outlet}
          timeout: 60 s
        - transport: {arm: left, object: pot, to: spice_dispenser.pot_clear}
          name: pot out from under the head (clear of the salamander for the turn)
    name: sweeten the batter under the dispenser
  - parallel:
      left:
        - use: motions/park_tool.yaml
          with: {arm: left, tool: pot, at: rotating_pot.mount}
        - move: {arm: left, pose: ready}
    name: pot onto the mixer
  - appliance: {device: rotating_pot, command: spin, speed: "${mix_speed}", duration: "${mix_time}"}
  - wait: {until: rotating_pot.spin_done, timeout: 10 min}

  # Batter into the tray on the trolley.
  - parallel:
      left:
        - tool_change: {arm: left, tool: pot}
        - transport: {arm: left, object: pot, to: rotating_pot.pot_carry}
    name: fetch the mixed batter
  - parallel:
      left:
        - transport: {arm: left, object: pot, to: trolley.tray_pour}
          name: pot high above the tray (clear of the box beside it)
        - pour: {arm: left, object: pot, into: brownie_tray, angle: 130 deg, duration: 8 s}
        - transport: {arm: left, object: pot, to: trolley.pot_return}
          name: pot in front of the trolley (clear of the modules for the turn)
    name: batter into the tray
  - parallel:
      left:
        - use: motions/park_tool.yaml
          with: {arm: left, tool: pot, at: rotating_pot.mount}
        - move: {arm: left, pose: ready}
    name: pot back onto the mixer

  # Into the oven: door open, tray on the cavity floor, door closed, bake.
  - wait: {until: oven.at_temperature, timeout: 20 min}
  - appliance: {device: oven, command: open_door}
  - wait: {until: oven.door_open, timeout: 20 s}
  - parallel:
      right:
        - grasp: {arm: right, object: brownie_tray, at: trolley.tray}
        - transport: {arm: right, object: brownie_tray, to: trolley.tray_carry}
          name: tray low in front of the chest (clear of the modules for the turn)
    name: pick up the tray
  - parallel:
      left:
        - move: {arm: left, to: rotating_pot.hand_rest}
          name: empty arm beside the mixer (the waist faces mixer and oven)
      right:
        - transport: {arm: right, object: brownie_tray, to: oven.tray_slot, via: [oven.tray_front]}
          name: tray in under the salamander
        - release: {arm: right, object: brownie_tray}
        - move: {arm: right, to: oven.tray_front}
          name: gripper out of the cavity
        - move: {arm: right, pose: ready}
    name: tray into the oven
  - appliance: {device: oven, command: close_door}
  - appliance: {device: oven, command: start_timer, duration: "${bake_time}"}
  - wait: {until: oven.timer_done, timeout: 40 min}

  # Out of the oven onto the trolley.
  - appliance: {device: oven, command: open_door}
  - wait: {until: oven.door_open, timeout: 20 s}
  - parallel:
      left:
        - move: {arm: left, to: rotating_pot.hand_rest}
          name: empty arm beside the mixer (the waist faces mixer and oven)
      right:
        - move: {arm: right, to: oven.tray_front}
          name: gripper before the cavity
        - grasp: {arm: right, object: brownie_tray, at: oven.tray_slot}
          retry: 1
        - transport: {arm: right, object: brownie_tray, to: oven.tray_front}
          name: tray out in front of the oven
        - transport: {arm: right, object: brownie_tray, to: oven.tray_out}
          name: tray low in front of the chest (clear of the modules for the turn)
    name: tray out of the oven
  - parallel:
      right:
        - use: motions/place.yaml
          with: {arm: right, object: brownie_tray, at: trolley.tray}
        - move: {arm: right, pose: ready}
    name: serve the brownie on the trolley
  - appliance: {device: oven, command: close_door}
  - appliance: {device: oven, command: "off"}
  - move: {arm: left, pose: home}
  - move: {arm: right, pose: home}
  - appliance: {device: trolley, command: advance}
