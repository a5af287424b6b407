yori: 1
kind: recipe
name: wobble_demo
kitchen: kitchens/yori_cell.yaml
steps:
  - move: {arm: left, pose: ready}
  - wobble: {arm: right}
