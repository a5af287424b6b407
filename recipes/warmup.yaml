# yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
# A short dry run of the cell: the fryer starts heating while both arms go to their ready
# poses (in parallel, after the waist has turned) and come home. The quickstart demo.
yori: 1
kind: recipe
name: warmup
description: Preheat the fryer and exercise both arms, the waist and the executor.
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}
    name: preheat fryer
  - move: {arm: left, pose: ready}
  - parallel:
      left:
        - move: {arm: left, pose: home}
      right:
        - move: {arm: right, pose: ready}
    name: swap arms
  - wait: {duration: 1 s}
  - move: {arm: right, pose: home}
