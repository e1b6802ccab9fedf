# Every study room, for the study-to-kitchen split (train on this, test on kitchen_all).
families: [study]
rooms: all
count: 8000
seed: 3
