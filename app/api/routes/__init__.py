"""The API's routes, by what they answer: estimates, the model, sizing, stored devices."""
