# Negative recipe of the physics level: at the "ready" pose the left forearm rests on the deep
# fryer's front vat wall (about 20 N in the simulation), an unplanned contact (P004, line 8).
yori: 1
kind: recipe
name: forearm_contact
kitchen: kitchens/yori_cell.yaml
steps:
  - move: {arm: left, pose: ready}
  - wait: {duration: 0.3 s}
