# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# Brownie (seed Fig. 3.1): batter sweetened under the dispenser and mixed in the rotating
# mixer's detachable pot, poured into the tray, baked in the convection oven.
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
  - tool_change: {arm: right, tool: pot}
  - parallel:
      right:
        - transport: {arm: right, object: pot, to: spice_dispenser.outlet}
        - dispense: {spice: sugar, amount: 40 g, arm: right, container: pot}
          timeout: 60 s
    name: sweeten the batter under the dispenser
  - use: motions/park_tool.yaml
    with: {arm: right, tool: pot, at: rotating_pot.mount}
  - appliance: {device: rotating_pot, command: spin, speed: "${mix_speed}", duration: "${mix_time}"}
  - wait: {until: rotating_pot.spin_done, timeout: 10 min}
  - tool_change: {arm: right, tool: pot}
  - parallel:
      right:
        - transport: {arm: right, object: pot, to: processor.chamber}
          name: pot over to the trolley side
        - pour: {arm: right, object: pot, into: brownie_tray, angle: 130 deg, duration: 8 s}
    name: batter into the tray
  - use: motions/park_tool.yaml
    with: {arm: right, tool: pot, at: rotating_pot.mount}

  # Into the oven: door open, tray on the cavity floor, door closed, bake.
  - wait: {until: oven.at_temperature, timeout: 20 min}
  - appliance: {device: oven, command: open_door}
  - wait: {until: oven.door_open, timeout: 20 s}
  - use: motions/pick.yaml
    with: {arm: right, object: brownie_tray, at: trolley.tray}
  - use: motions/place.yaml
    with: {arm: right, object: brownie_tray, at: oven.tray_slot}
  - move: {arm: right, pose: ready}
  - appliance: {device: oven, command: close_door}
  - appliance: {device: oven, command: start_timer, duration: "${bake_time}"}
  - wait: {until: oven.timer_done, timeout: 40 min}

  # Out of the oven onto the trolley.
  - appliance: {device: oven, command: open_door}
  - wait: {until: oven.door_open, timeout: 20 s}
  - use: motions/pick.yaml
    with: {arm: right, object: brownie_tray, at: oven.tray_slot}
    retry: 1
  - use: motions/place.yaml
    with: {arm: right, object: brownie_tray, at: trolley.tray}
  - appliance: {device: oven, command: close_door}
  - appliance: {device: oven, command: "off"}
  - move: {arm: right, pose: home}
  - appliance: {device: trolley, command: advance}
