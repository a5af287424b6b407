# A recipe using the third-party `stir` skill (tests/engine/test_plugin_skill.py).
yori: 1
kind: recipe
name: stir_demo
kitchen: kitchens/yori_cell.yaml
steps:
  - stir: {arm: left, at: rotating_pot.drop, radius: 3 cm, depth: 2 cm, turns: 2}
    name: stir the pot
  - move: {arm: left, pose: home}
