# expect: S002 2:1
yori: 1
kind: recipe
name: broken
