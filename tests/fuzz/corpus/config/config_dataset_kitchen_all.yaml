# Every kitchen room, for the kitchen-to-study split (train on this, test on study_all).
families: [kitchen]
rooms: all
count: 8000
seed: 2
